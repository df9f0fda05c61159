; expect 31 5:10 function value '(total-cost)' given twice
; domain ../good/domain.pddl
(define (problem p) (:domain rovers-lite)
  (:init (= (total-cost) 0)
         (= (total-cost) 1))
  (:goal (and)))
