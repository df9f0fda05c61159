; nothing but comments here
;; (define (domain d)) is commented out
