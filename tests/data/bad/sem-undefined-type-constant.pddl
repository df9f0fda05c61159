; expect 31 6:15 undefined type 'city'
; problem ../good/problem.pddl
(define (domain d)
  (:requirements :strips :typing)
  (:types place thing - object)
  (:constants paris - city)
  (:predicates (at ?t - thing ?p - place) (free ?t - thing))
)
