; expect 31 8:20 'not' takes exactly 1 condition
; problem ../good/problem.pddl
(define (domain d)
  (:requirements :strips :typing)
  (:types place thing - object)
  (:predicates (at ?t - thing ?p - place) (free ?t - thing))
  (:action a :parameters (?x - thing)
    :precondition (not (free ?x) (free ?x))
    :effect (free ?x)))
