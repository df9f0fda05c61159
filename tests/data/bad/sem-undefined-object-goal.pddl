; expect 31 6:22 undefined object 'w7'
; domain ../good/domain.pddl
(define (problem p) (:domain rovers-lite)
  (:objects r1 - rover w1 - place)
  (:init (at r1 w1))
  (:goal (and (at r1 w7))))
