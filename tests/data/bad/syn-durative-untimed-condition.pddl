; expect 31 7:37 expected '(at start ...)', '(over all ...)' or '(at end ...)'
; problem ../good/problem.pddl
(define (domain d)
  (:requirements :strips :durative-actions)
  (:predicates (p) (q))
  (:durative-action a :parameters () :duration (= ?duration 1)
    :condition (and (at start (p)) (q)) :effect (at end (q))))
