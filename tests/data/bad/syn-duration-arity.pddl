; expect 31 7:62 '/' takes two operands, found 3
; problem ../good/problem.pddl
(define (domain d)
  (:requirements :strips :durative-actions)
  (:predicates (p))
  (:functions (f))
  (:durative-action a :parameters () :duration (= ?duration (/ (f) 2 3))
    :condition (at start (p)) :effect (at end (p))))
