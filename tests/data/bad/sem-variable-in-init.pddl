; expect 31 5:19 variable '?w' in ':init'
; domain ../good/domain.pddl
(define (problem p) (:domain rovers-lite)
  (:objects w1 w2 - place)
  (:init (road w1 ?w))
  (:goal (and)))
