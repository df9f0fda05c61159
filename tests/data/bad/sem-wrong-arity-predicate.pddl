; expect 31 8:19 wrong number of arguments for predicate 'at': expected 2, found 1
; problem ../good/problem.pddl
(define (domain d)
  (:requirements :strips :typing)
  (:types place thing - object)
  (:predicates (at ?t - thing ?p - place) (free ?t - thing))
  (:action a :parameters (?x - thing)
    :precondition (at ?x)
    :effect (free ?x)))
