; expect 31 7:29 unbound variable '?y'
; problem ../good/problem.pddl
(define (domain d)
  (:requirements :strips :durative-actions)
  (:predicates (p ?x))
  (:durative-action a :parameters (?x) :duration (= ?duration 1)
    :condition (over all (p ?y)) :effect (at end (p ?x))))
