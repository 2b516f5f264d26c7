; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 03-drop-third-term.smt2
; proof: thm-1 (claims: thm-1, thm-1-proof, sec-4.1.4)
; step 03-drop-third-term: second display, line 1 (termwise): the third inner product is <= 0 (entries of M^t - P_hat^t are <= 0 by construction, R_hat >= 0), so it is dropped
; lemmas: power_range, inner_sign, series_monotone
; termwise: the goal holds for the generic term; lemma series_monotone gives the sums: (<= L3 L4)
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const gamma Real) ; discount, 0 <= gamma < 1
(declare-const i1 Real) ; <P^t_{s0} - M^t_{s0}, R>
(declare-const i2 Real) ; <M^t_{s0}, R - R_hat>
(declare-const i3 Real) ; <M^t_{s0} - P_hat^t_{s0}, R_hat>
(declare-const w Real) ; gamma^t at the generic step t
(assert (=> (and (>= gamma 0.0) (<= gamma 1.0)) (and (>= w 0.0) (<= w 1.0)))) ; [lemma: power_range] w = gamma^t lies in [0, 1]
(assert (and (>= gamma 0.0) (< gamma 1.0))) ; [domain] 0 <= gamma < 1
(assert (<= i3 0.0)) ; [lemma: inner_sign] M^t - P_hat^t <= 0 entrywise (M^t = min(P^t, P_hat^t)) and R_hat >= 0 (rewards in [0, 1])
(define-fun goal () Bool (<= (* w (+ (+ i1 i2) i3)) (* w (+ i1 i2))))
(assert (not goal))
(check-sat)
