; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 08-at-eps-t-zero.smt2
; proof: sec-B.2-tight (claims: sec-B.2-tight)
; step 08-at-eps-t-zero: at eps_T = 0 the printed form divides by zero; the sum it comes from is eps_R H (the limit of the printed form)
; lemmas: geometric_finite, series_linear
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const G Real) ; sum_{t<H} (1 - eps_T/2)^t
(declare-const H Real) ; the horizon, an integer >= 1
(declare-const L5 Real) ; sum on line 8
(declare-const eps_R Real) ; sup reward error at every step
(declare-const eps_T Real) ; L1 transition error at every step
(declare-const q Real) ; 1 - eps_T/2
(declare-const q_H Real) ; (1 - eps_T/2)^H
(assert (>= H 1.0)) ; [domain] H >= 1
(assert (and (>= eps_T 0.0) (<= eps_T 2.0))) ; [domain] 0 <= eps_T <= 2
(assert (and (>= eps_R 0.0) (<= eps_R 1.0))) ; [domain] 0 <= eps_R <= 1
(assert (= eps_T 0.0)) ; [premise: eps_T = 0]
(assert (= q (- 1.0 (/ eps_T 2.0)))) ; [definition: q = 1]
(assert (let ((a!1 (=> (distinct q 1.0) (= (* G (- 1.0 q)) (- 1.0 q_H)))))
  (and a!1 (=> (= q 1.0) (= G H))))) ; [lemma: geometric_finite] sum_{t<H} 1 = H
(assert (= L5 (+ H (* (- eps_R 1.0) G)))) ; [lemma: series_linear] line 9
(define-fun goal () Bool (= L5 (* eps_R H)))
(assert (not goal))
(check-sat)
