; expect 31 8:19 'or' is a condition, not an effect
; problem ../good/problem.pddl
(define (domain d)
  (:requirements :strips :typing)
  (:types place thing - object)
  (:predicates (at ?t - thing ?p - place) (free ?t - thing))
  (:action a :parameters (?x - thing)
    :effect (and (or (free ?x)))))
