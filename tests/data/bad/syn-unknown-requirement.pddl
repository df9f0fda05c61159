; expect 31 4:26 unknown requirement ':strips-plus'
; problem ../good/problem.pddl
(define (domain d)
  (:requirements :strips :strips-plus)
  (:predicates (p)))
