; expect 31 7:1 unexpected text after the end
; problem ../good/problem.pddl
(define (domain d)
  (:requirements :strips :typing)
  (:predicates (at ?t - thing ?p - place) (free ?t - thing))
)
(:action a)
