; expect 31 7:51 durative action 'a' has no ':duration'
; problem ../good/problem.pddl
(define (domain d)
  (:requirements :strips :durative-actions)
  (:predicates (p) (q))
  (:durative-action a :parameters ()
    :condition (at start (p)) :effect (at end (q))))
