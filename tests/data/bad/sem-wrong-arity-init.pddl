; expect 31 5:10 wrong number of arguments for predicate 'road': expected 2, found 3
; domain ../good/domain.pddl
(define (problem p) (:domain rovers-lite)
  (:objects w1 w2 - place)
  (:init (road w1 w2 home))
  (:goal (and)))
