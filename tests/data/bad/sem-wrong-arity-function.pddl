; expect 31 9:51 wrong number of arguments for function 'cost': expected 1, found 0
; problem ../good/problem.pddl
(define (domain d)
  (:requirements :strips :typing :action-costs)
  (:types place thing - object)
  (:predicates (at ?t - thing ?p - place) (free ?t - thing))
  (:functions (total-cost) (cost ?x - thing))
  (:action a :parameters (?x - thing)
    :effect (and (free ?x) (increase (total-cost) (cost)))))
