; expect 31 7:40 'over all' is a condition, not an effect
; problem ../good/problem.pddl
(define (domain d)
  (:requirements :strips :durative-actions)
  (:predicates (p) (q))
  (:durative-action a :parameters () :duration (= ?duration 1)
    :condition (at start (p)) :effect (over all (q))))
