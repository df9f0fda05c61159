; expect 31 5:32 undefined function 'fuel'
; domain ../good/domain.pddl
(define (problem p) (:domain rovers-lite)
  (:objects r1 - rover)
  (:init (= (total-cost) 0) (= (fuel r1) 5))
  (:goal (and)))
