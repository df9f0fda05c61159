; expect 31 7:45 expected '(at start ...)' or '(at end ...)'
; problem ../good/problem.pddl
(define (domain d)
  (:requirements :strips :durative-actions)
  (:predicates (p) (q))
  (:durative-action a :parameters () :duration (= ?duration 1)
    :condition (at start (p)) :effect (and (q))))
