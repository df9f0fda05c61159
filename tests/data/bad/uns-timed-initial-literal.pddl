; expect 34 5:20 timed initial literals '(at TIME (...))' are not supported
; domain ../good/domain.pddl
(define (problem p) (:domain rovers-lite)
  (:objects r1 - rover)
  (:init (free r1) (at 10 (free r1)))
  (:goal (and)))
