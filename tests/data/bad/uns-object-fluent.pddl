; expect 34 7:25 object fluents
; problem ../good/problem.pddl
(define (domain d)
  (:requirements :strips :typing)
  (:types place)
  (:predicates (p))
  (:functions (where) - place))
