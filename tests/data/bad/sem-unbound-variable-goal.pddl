; expect 31 6:16 unbound variable '?r'
; domain ../good/domain.pddl
(define (problem p) (:domain rovers-lite)
  (:objects r1 - rover)
  (:init (free r1))
  (:goal (free ?r)))
