; expect 31 4:24 undefined type 'robot'
; domain ../good/domain.pddl
(define (problem p) (:domain rovers-lite)
  (:objects r1 - rover r2 - robot)
  (:init)
  (:goal (and)))
