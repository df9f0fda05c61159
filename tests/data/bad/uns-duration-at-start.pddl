; expect 34 6:49 a duration constraint 'at start' or 'at end'
; problem ../good/problem.pddl
(define (domain d)
  (:requirements :strips :durative-actions)
  (:predicates (p) (q))
  (:durative-action a :parameters () :duration (at start (= ?duration 5))
    :condition (at start (p)) :effect (at end (q))))
