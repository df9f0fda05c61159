; expect 31 5:25 (free r1) is both true and false in ':init'
; domain ../good/domain.pddl
(define (problem p) (:domain rovers-lite)
  (:objects r1 - rover)
  (:init (free r1) (not (free r1)))
  (:goal (and)))
