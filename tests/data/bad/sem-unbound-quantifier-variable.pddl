; expect 31 8:60 unbound variable '?y'
; problem ../good/problem.pddl
(define (domain d)
  (:requirements :strips :typing :existential-preconditions)
  (:types place thing - object)
  (:predicates (at ?t - thing ?p - place) (free ?t - thing))
  (:action a :parameters (?x - thing ?p - place)
    :precondition (and (exists (?y - thing) (free ?y)) (at ?y ?p))
    :effect (free ?x)))
