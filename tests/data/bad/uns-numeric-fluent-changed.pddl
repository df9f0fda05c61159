; expect 34 8:48 effect 'decrease'
; problem ../good/problem.pddl
(define (domain d)
  (:requirements :strips :durative-actions :numeric-fluents)
  (:predicates (p))
  (:functions (fuel))
  (:durative-action a :parameters () :duration (= ?duration 1)
    :condition (at start (p)) :effect (at end (decrease (fuel) 1))))
