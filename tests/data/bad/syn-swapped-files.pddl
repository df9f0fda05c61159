; expect 31 3:10 swapped
; problem ../good/problem.pddl
(define (problem p) (:domain d) (:init) (:goal (and)))
