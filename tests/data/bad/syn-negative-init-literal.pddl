; expect 31 5:11 negative literal '(not ...)' in ':init'
; domain ../good/domain.pddl
(define (problem p) (:domain rovers-lite)
  (:objects r1 - rover)
  (:init (not (free r1)))
  (:goal (and)))
