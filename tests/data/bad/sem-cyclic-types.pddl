; expect 31 5:11 cyclic type hierarchy
; problem ../good/problem.pddl
(define (domain d)
  (:requirements :strips :typing)
  (:types place - thing
          thing - place)
  (:predicates (at ?t - thing ?p - place) (free ?t - thing))
)
