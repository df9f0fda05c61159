; expect 31 8:26 unbound variable '?p'
; problem ../good/problem.pddl
(define (domain d)
  (:requirements :strips :typing)
  (:types place thing - object)
  (:predicates (at ?t - thing ?p - place) (free ?t - thing))
  (:action a :parameters (?x - thing)
    :precondition (at ?x ?p)
    :effect (free ?x)))
