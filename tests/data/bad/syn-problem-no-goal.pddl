; expect 31 3:1 no '(:goal ...)' section
; domain ../good/domain.pddl
(define (problem p) (:domain rovers-lite)
  (:objects r1 - rover)
  (:init (free r1)))
