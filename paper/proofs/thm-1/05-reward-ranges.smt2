; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 05-reward-ranges.smt2
; proof: thm-1 (claims: thm-1, thm-1-proof, sec-4.1.4)
; step 05-reward-ranges: second display, line 3 (termwise): ||R||_inf <= 1 and ||R - R_hat||_inf <= eps_R
; lemmas: power_range, series_monotone
; termwise: the goal holds for the generic term; lemma series_monotone gives the sums: (<= L5 L6)
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const dinf Real) ; ||R - R_hat||_inf
(declare-const eps_R Real) ; sup reward error (Eq. 4.3)
(declare-const gamma Real) ; discount, 0 <= gamma < 1
(declare-const nM Real) ; ||M^t_{s0}||_1
(declare-const nPM Real) ; ||P^t_{s0} - M^t_{s0}||_1
(declare-const rinf Real) ; ||R||_inf
(declare-const w Real) ; gamma^t at the generic step t
(assert (=> (and (>= gamma 0.0) (<= gamma 1.0)) (and (>= w 0.0) (<= w 1.0)))) ; [lemma: power_range] w = gamma^t lies in [0, 1]
(assert (and (>= gamma 0.0) (< gamma 1.0))) ; [domain] 0 <= gamma < 1
(assert (and (>= rinf 0.0) (<= rinf 1.0))) ; [premise: Theorem 1] 0 <= R <= 1
(assert (<= dinf eps_R)) ; [premise: Eq. 4.3]
(assert (and (>= nPM 0.0) (>= nM 0.0))) ; [domain] norms are non-negative
(define-fun goal () Bool (<= (* w (+ (* nPM rinf) (* nM dinf))) (* w (+ nPM (* nM eps_R)))))
(assert (not goal))
(check-sat)
