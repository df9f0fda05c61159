; expect 31 9:37 argument 1 of predicate 'free' has the wrong type: 'base' is of type 'place'
; problem ../good/problem.pddl
(define (domain d)
  (:requirements :strips :typing)
  (:types place thing - object)
  (:constants base - place)
  (:predicates (at ?t - thing ?p - place) (free ?t - thing))
  (:action a :parameters (?x - thing)
    :effect (and (at ?x base) (free base))))
