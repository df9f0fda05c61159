; expect 31 9:52 undefined function 'distance'
; problem ../good/problem.pddl
(define (domain d)
  (:requirements :strips :typing :action-costs)
  (:types place thing - object)
  (:predicates (at ?t - thing ?p - place) (free ?t - thing))
  (:functions (total-cost))
  (:action a :parameters (?x - thing ?p - place)
    :effect (and (at ?x ?p) (increase (total-cost) (distance ?p ?p)))))
