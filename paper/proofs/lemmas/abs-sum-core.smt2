; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 abs-sum-core.smt2
; proof: lemmas
; step abs-sum-core: |a + b| <= |a| + |b| (induction gives abs_sum)
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const a Real)
(declare-const b Real)
(define-fun goal () Bool (<= (ite (>= (+ a b) 0.0) (+ a b) (- (+ a b)))
    (+ (ite (>= a 0.0) a (- a)) (ite (>= b 0.0) b (- b)))))
(assert (not goal))
(check-sat)
