; expect 31 8:19 'not' in an effect takes an atom
; problem ../good/problem.pddl
(define (domain d)
  (:requirements :strips :typing)
  (:types place thing - object)
  (:predicates (at ?t - thing ?p - place) (free ?t - thing))
  (:action a :parameters (?x - thing)
    :effect (not (and (free ?x)))))
