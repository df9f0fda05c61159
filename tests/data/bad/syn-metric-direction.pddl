; expect 31 6:12 expected 'minimize' or 'maximize'
; domain ../good/domain.pddl
(define (problem p) (:domain rovers-lite)
  (:init)
  (:goal (and))
  (:metric minimise (total-cost)))
