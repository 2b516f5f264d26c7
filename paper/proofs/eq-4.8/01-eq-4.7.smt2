; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 01-eq-4.7.smt2
; proof: eq-4.8 (claims: eq-4.8)
; step 01-eq-4.7: Eq. 4.7 (termwise): |p_i - p_bar_i| = p_i - p_bar_i, because p_bar_i <= p_i; summed: ||p - p_bar||_1 = ||p||_1 - ||p_bar||_1
; lemmas: series_linear
; termwise: the goal holds for the generic term; lemma series_linear gives the sums: (= npm (- np nbar))
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const p_i Real) ; p_i
(declare-const ph_i Real) ; p_hat_i
(assert (and (>= p_i 0.0) (>= ph_i 0.0))) ; [domain] probabilities are non-negative
(define-fun goal () Bool (let ((a!1 (>= (- p_i (ite (<= p_i ph_i) p_i ph_i)) 0.0))
      (a!2 (- (- p_i (ite (<= p_i ph_i) p_i ph_i)))))
(let ((a!3 (ite a!1 (- p_i (ite (<= p_i ph_i) p_i ph_i)) a!2)))
  (= a!3 (- p_i (ite (<= p_i ph_i) p_i ph_i))))))
(assert (not goal))
(check-sat)
