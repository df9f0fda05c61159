; expect 34 6:4 derived predicates
; problem ../good/problem.pddl
(define (domain d)
  (:requirements :strips)
  (:predicates (p) (q))
  (:derived (q) (p)))
