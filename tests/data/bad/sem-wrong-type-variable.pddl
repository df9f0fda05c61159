; expect 31 8:20 argument 2 of predicate 'at' has the wrong type: '?y' is of type 'thing', expected 'place'
; problem ../good/problem.pddl
(define (domain d)
  (:requirements :strips :typing)
  (:types place thing - object)
  (:predicates (at ?t - thing ?p - place) (free ?t - thing))
  (:action a :parameters (?x ?y - thing)
    :effect (at ?x ?y)))
