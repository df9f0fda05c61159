; expect 31 9:51 negative action cost
; problem ../good/problem.pddl
(define (domain d)
  (:requirements :strips :typing :action-costs)
  (:types place thing - object)
  (:predicates (at ?t - thing ?p - place) (free ?t - thing))
  (:functions (total-cost))
  (:action a :parameters (?x - thing)
    :effect (and (free ?x) (increase (total-cost) -1))))
