; expect 34 8:14 a conditional effect whose condition and effect are not both at start or both at end
; problem ../good/problem.pddl
(define (domain d)
  (:requirements :strips :durative-actions)
  (:predicates (p) (q))
  (:durative-action a :parameters () :duration (= ?duration 1)
    :condition (at start (p))
    :effect (when (at start (p)) (at end (q)))))
