; expect 34 4:26 requirement ':derived-predicates' is not supported
; problem ../good/problem.pddl
(define (domain d)
  (:requirements :strips :derived-predicates)
  (:predicates (p)))
