; expect 31 6:11 duplicate type 'thing'
; problem ../good/problem.pddl
(define (domain d)
  (:requirements :strips :typing)
  (:types place thing - object
          thing - place)
  (:predicates (at ?t - thing ?p - place) (free ?t - thing))
)
