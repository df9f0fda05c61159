; expect 31 6:10 undefined predicate 'parked'
; domain ../good/domain.pddl
(define (problem p) (:domain rovers-lite)
  (:objects r1 - rover)
  (:init (free r1)
         (parked r1))
  (:goal (and)))
