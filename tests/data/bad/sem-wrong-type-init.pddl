; expect 31 5:16 argument 1 of predicate 'free' has the wrong type: 'w1' is of type 'place', expected 'rover'
; domain ../good/domain.pddl
(define (problem p) (:domain rovers-lite)
  (:objects r1 - rover w1 - place)
  (:init (free w1))
  (:goal (and)))
