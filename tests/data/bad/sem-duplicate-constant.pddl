; expect 31 6:40 duplicate constant 'base'
; problem ../good/problem.pddl
(define (domain d)
  (:requirements :strips :typing)
  (:types place thing - object)
  (:constants base - place box - thing base - place)
  (:predicates (at ?t - thing ?p - place) (free ?t - thing))
)
