; expect 31 8:33 undefined predicate 'busy'
; problem ../good/problem.pddl
(define (domain d)
  (:requirements :strips :typing)
  (:types place thing - object)
  (:predicates (at ?t - thing ?p - place) (free ?t - thing))
  (:action a :parameters (?x - thing)
    :effect (and (free ?x) (not (busy ?x)))))
