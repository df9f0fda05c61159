; expect 31 6:61 negative duration -2
; problem ../good/problem.pddl
(define (domain d)
  (:requirements :strips :durative-actions)
  (:predicates (p) (q))
  (:durative-action a :parameters () :duration (= ?duration -2)
    :condition (at start (p)) :effect (at end (q))))
