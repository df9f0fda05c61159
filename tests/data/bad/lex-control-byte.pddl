; expect 31 4:21 not a text file
; problem ../good/problem.pddl
(define (domain d)
  (:requirements :strips))
