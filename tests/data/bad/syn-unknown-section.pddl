; expect 31 5:4 unknown domain section ':predicate'
; problem ../good/problem.pddl
(define (domain d)
  (:requirements :strips)
  (:predicate (p)))
