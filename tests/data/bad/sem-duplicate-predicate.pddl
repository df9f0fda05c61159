; expect 31 7:16 duplicate predicate 'free' with other parameters
; problem ../good/problem.pddl
(define (domain d)
  (:requirements :strips :typing)
  (:types place thing - object)
  (:predicates (at ?t - thing ?p - place) (free ?t - thing)
               (free ?p - place)))
