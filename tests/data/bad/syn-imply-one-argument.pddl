; expect 31 8:20 'imply' takes exactly 2 conditions
; problem ../good/problem.pddl
(define (domain d)
  (:requirements :strips :typing :disjunctive-preconditions)
  (:types place thing - object)
  (:predicates (at ?t - thing ?p - place) (free ?t - thing))
  (:action a :parameters (?x - thing)
    :precondition (imply (free ?x))
    :effect (free ?x)))
