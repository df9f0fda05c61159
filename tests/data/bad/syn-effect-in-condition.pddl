; expect 31 8:20 'when' is an effect, not a condition
; problem ../good/problem.pddl
(define (domain d)
  (:requirements :strips :typing)
  (:types place thing - object)
  (:predicates (at ?t - thing ?p - place) (free ?t - thing))
  (:action a :parameters (?x - thing)
    :precondition (when (free ?x) (free ?x))
    :effect (free ?x)))
