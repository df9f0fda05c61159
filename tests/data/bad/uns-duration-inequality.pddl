; expect 34 6:49 duration inequalities
; problem ../good/problem.pddl
(define (domain d)
  (:requirements :strips :durative-actions)
  (:predicates (p) (q))
  (:durative-action a :parameters () :duration (<= ?duration 5)
    :condition (at start (p)) :effect (at end (q))))
