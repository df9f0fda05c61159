; expect 31 8:4 duplicate action 'a'
; problem ../good/problem.pddl
(define (domain d)
  (:requirements :strips :typing)
  (:types place thing - object)
  (:predicates (at ?t - thing ?p - place) (free ?t - thing))
  (:action a :parameters (?x - thing) :effect (free ?x))
  (:action a :parameters (?x - thing) :effect (not (free ?x))))
