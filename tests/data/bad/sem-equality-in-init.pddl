; expect 31 5:23 '=' in ':init' is not allowed
; domain ../good/domain.pddl
(define (problem p) (:domain rovers-lite)
  (:objects w1 w2 - place)
  (:init (road w1 w2) (= w1 w2))
  (:goal (and)))
