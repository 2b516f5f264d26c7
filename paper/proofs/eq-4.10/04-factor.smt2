; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 04-factor.smt2
; proof: eq-4.10 (claims: eq-4.10, sec-4.1.2-chain)
; step 04-factor: line 4 = line 5 (termwise): min(m p, m p_hat) = m min(p, p_hat) for m >= 0
; lemmas: series_linear
; termwise: the goal holds for the generic term; lemma series_linear gives the sums: (= N4 N5)
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const A Real) ; P^t_{s0,s}
(declare-const Ah Real) ; P_hat^t_{s0,s}
(declare-const p Real) ; P_{s,s'}
(declare-const ph Real) ; P_hat_{s,s'}
(assert (and (>= A 0.0) (>= Ah 0.0) (>= p 0.0) (>= ph 0.0))) ; [domain] probabilities are non-negative
(define-fun goal () Bool (let ((a!1 (<= (* (ite (<= A Ah) A Ah) p) (* (ite (<= A Ah) A Ah) ph))))
(let ((a!2 (ite a!1 (* (ite (<= A Ah) A Ah) p) (* (ite (<= A Ah) A Ah) ph))))
  (= a!2 (* (ite (<= A Ah) A Ah) (ite (<= p ph) p ph))))))
(assert (not goal))
(check-sat)
