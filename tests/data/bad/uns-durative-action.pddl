; expect 34 6:4 durative actions
; problem ../good/problem.pddl
(define (domain d)
  (:requirements :strips)
  (:predicates (p))
  (:durative-action a :parameters () :duration (= ?duration 1)
    :condition (and) :effect (at end (p))))
