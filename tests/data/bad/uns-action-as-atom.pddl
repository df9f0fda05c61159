; expect 34 8:45 'go' is an action, not a predicate
; problem ../good/problem.pddl
(define (domain d)
  (:requirements :strips :typing :universal-preconditions :negative-preconditions)
  (:types place thing - object)
  (:predicates (at ?t - thing ?p - place) (free ?t - thing))
  (:action go :parameters (?x - thing)
    :precondition (forall (?y - thing) (not (go ?y)))
    :effect (free ?x)))
