; expect 31 6:4 section ':goal' given twice
; domain ../good/domain.pddl
(define (problem p) (:domain rovers-lite)
  (:init)
  (:goal (and))
  (:goal (and)))
