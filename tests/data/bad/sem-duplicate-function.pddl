; expect 31 7:28 duplicate function 'total-cost'
; problem ../good/problem.pddl
(define (domain d)
  (:requirements :strips :typing :action-costs)
  (:types place thing - object)
  (:predicates (at ?t - thing ?p - place) (free ?t - thing))
  (:functions (total-cost) (total-cost))
)
