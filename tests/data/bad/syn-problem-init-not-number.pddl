; expect 31 4:26 a number
; domain ../good/domain.pddl
(define (problem p) (:domain rovers-lite)
  (:init (= (total-cost) zero))
  (:goal (and)))
