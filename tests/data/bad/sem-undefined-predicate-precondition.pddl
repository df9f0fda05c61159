; expect 31 8:34 undefined predicate 'at-robot'
; problem ../good/problem.pddl
(define (domain d)
  (:requirements :strips :typing)
  (:types place thing - object)
  (:predicates (at ?t - thing ?p - place) (free ?t - thing))
  (:action a :parameters (?x - thing ?p - place)
    :precondition (and (free ?x) (at-robot ?x ?p))
    :effect (at ?x ?p)))
