; expect 31 5:24 duplicate object 'w1'
; domain ../good/domain.pddl
(define (problem p) (:domain rovers-lite)
  (:objects w1 w2 - place
            r1 - rover w1 - place)
  (:init)
  (:goal (and)))
