; expect 31 7:38 duplicate parameter '?x' in action 'a'
; problem ../good/problem.pddl
(define (domain d)
  (:requirements :strips :typing)
  (:types place thing - object)
  (:predicates (at ?t - thing ?p - place) (free ?t - thing))
  (:action a :parameters (?x - thing ?x - place)
    :effect (free ?x)))
