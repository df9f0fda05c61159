; expect 31 6:25 undefined predicate 'done'
; domain ../good/domain.pddl
(define (problem p) (:domain rovers-lite)
  (:objects r1 - rover)
  (:init (free r1))
  (:goal (and (free r1) (done r1))))
