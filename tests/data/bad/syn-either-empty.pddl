; expect 31 6:33 '(either)' names no type
; problem ../good/problem.pddl
(define (domain d)
  (:requirements :strips :typing)
  (:types place thing - object)
  (:predicates (at ?t - (either ) ?p - place)))
