; simlemma proof certificate, SMT-LIB 2. Re-run with: z3 12-witness-gap.smt2
; proof: sec-B.2-tight (claims: sec-B.2-tight)
; step 12-witness-gap: at step 0 (n = H, eps_T > 0) the gap H - (1 - eps_R) G_H is the printed bound
; lemmas: geometric_finite
; expected answer: unsat: the goal follows from the hypotheses
; without the line (assert (not goal)) the hypotheses alone answer sat (they are consistent: the step is not vacuous)
(set-option :timeout 20000)
(declare-const B Real) ; the printed bound
(declare-const Gn Real) ; sum_{t<n} q^t
(declare-const H Real) ; the horizon, an integer >= 1
(declare-const Vn Real) ; V(s1) with n steps to go
(declare-const Wn Real) ; V_hat(s1) with n steps to go
(declare-const eps_R Real) ; sup reward error at every step
(declare-const eps_T Real) ; L1 transition error at every step
(declare-const n Real) ; steps to go
(declare-const q Real) ; 1 - eps_T/2
(declare-const q_H Real) ; q^H
(assert (and (>= eps_T 0.0) (<= eps_T 2.0))) ; [domain] 0 <= eps_T <= 2
(assert (and (>= eps_R 0.0) (<= eps_R 1.0))) ; [domain] 0 <= eps_R <= 1
(assert (= q (- 1.0 (/ eps_T 2.0)))) ; [definition: q]
(assert (>= H 1.0)) ; [domain] H >= 1
(assert (> eps_T 0.0)) ; [premise: eps_T > 0]
(assert (= n H)) ; [definition: n = H]
(assert (and (= Vn n) (= Wn (* (- 1.0 eps_R) Gn)))) ; [step: 11-witness-values]
(assert (let ((a!1 (=> (distinct q 1.0) (= (* Gn (- 1.0 q)) (- 1.0 q_H)))))
  (and a!1 (=> (= q 1.0) (= Gn H))))) ; [lemma: geometric_finite] G_H
(assert (= B (- (* H 1.0) (* (- 1.0 eps_R) (/ 2.0 eps_T) (- 1.0 q_H))))) ; [definition: the printed closed form]
(define-fun goal () Bool (= (- Vn Wn) B))
(assert (not goal))
(check-sat)
