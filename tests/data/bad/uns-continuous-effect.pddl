; expect 34 9:51 continuous effects
; problem ../good/problem.pddl
(define (domain d)
  (:requirements :strips :durative-actions :continuous-effects)
  (:predicates (p))
  (:functions (fuel))
  (:durative-action a :parameters () :duration (= ?duration 1)
    :condition (at start (p))
    :effect (and (at end (p)) (increase (fuel) (* #t 2)))))
