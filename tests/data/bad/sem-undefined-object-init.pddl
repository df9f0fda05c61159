; expect 31 5:26 undefined object 'r9'
; domain ../good/domain.pddl
(define (problem p) (:domain rovers-lite)
  (:objects r1 - rover)
  (:init (free r1) (free r9))
  (:goal (and)))
